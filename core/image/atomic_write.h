#pragma once
/// \file Writing a file so that readers never see it half-written.
#include <functional>
#include <string>

namespace envy {

/// Writes \p path atomically: \p write is called with the name of a fresh temporary file in
/// the same directory (so the final rename() never crosses file systems), and that file is
/// renamed onto \p path only once \p write returned. If \p write throws, the temporary file is
/// removed and the exception propagates; an existing \p path is left untouched.
///
/// Parent directories are not created. Throws envy::Error(path, "cannot write (<reason>)")
/// when the directory is missing or not writable, or the rename fails.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tempPath)>& write);

}  // namespace envy
