// Tests for core/image/atomic_write.h.
#include "core/image/atomic_write.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "core/util/error.h"
#include "temp_dir.h"

namespace envy {
namespace {

std::string contents(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(AtomicWrite, WritesBesideTheTargetThenRenames) {
    test::TempDir dir;
    const std::string target = dir.file("out.txt");
    std::string seenTemp;
    writeFileAtomically(target, [&](const std::string& temp) {
        seenTemp = temp;
        EXPECT_EQ(std::filesystem::path(temp).parent_path(), dir.path());  // same directory: rename is atomic
        EXPECT_FALSE(std::filesystem::exists(target));                     // not visible while being written
        std::ofstream(temp) << "new";
    });
    EXPECT_EQ(contents(target), "new");
    EXPECT_FALSE(std::filesystem::exists(seenTemp));
    EXPECT_EQ(dir.list(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicWrite, AFailedWriteKeepsTheOldFileAndRemovesTheTemporary) {
    test::TempDir dir;
    const std::string target = dir.file("keep.txt");
    std::ofstream(target) << "old";
    EXPECT_THROW(writeFileAtomically(target,
                                     [&](const std::string& temp) {
                                         std::ofstream(temp) << "half-writ";
                                         throw std::runtime_error("disk full");
                                     }),
                 std::runtime_error);
    EXPECT_EQ(contents(target), "old");
    EXPECT_EQ(dir.list(), std::vector<std::string>{"keep.txt"});
}

TEST(AtomicWrite, MissingDirectoryIsAnError) {
    test::TempDir dir;
    const std::string target = dir.file("a/b.txt");
    try {
        writeFileAtomically(target, [](const std::string&) { FAIL() << "must not be called"; });
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), (target + ": cannot write (No such file or directory)").c_str());
    }
}

}  // namespace
}  // namespace envy

namespace envy {
namespace {

// Issue 12: a killed graph render left hidden temporaries in its output folder, some nested
// ("..x.exr.tmp-A-1.tmp-B-2"); the first write into the folder now sweeps those whose owner
// is gone.
TEST(AtomicWrite, TheFirstWriteIntoAFolderSweepsTemporariesOfEndedProcesses) {
    test::TempDir dir;
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    const std::string dead = std::to_string(child);
    for (const std::string& name : {".env.0001.exr.tmp-" + dead + "-0", "..env.0002.exr.tmp-" + dead + "-3.tmp-" + dead + "-4"})
        std::ofstream(dir.file(name)) << "partial";
    writeFileAtomically(dir.file("env.0003.exr"), [](const std::string& temp) { std::ofstream(temp) << "new"; });
    EXPECT_EQ(dir.list(), std::vector<std::string>{"env.0003.exr"});
}

}  // namespace
}  // namespace envy
