#pragma once
/// \file Temporary files that never outlive their process: the ones being written are
/// registered, and removed by a SIGINT/SIGTERM/SIGHUP handler before the process dies of the
/// signal; those a killed process (SIGKILL, a crash, a power cut) left behind are swept by the
/// next process that writes in the same folder.
///
/// Every temporary envyLight writes is named `.NAME.tmp-PID-N` beside its target NAME
/// (core/image/atomic_write.h, the layer sets), so its owner is known from its name.
#include <string>
#include <vector>

namespace envy {

/// Adds \p path to the files the signal handlers remove (a fixed table: no allocation in the
/// handler). Returns false, and the file is then not protected, if the table is full.
bool registerTempFile(const std::string& path);
/// Removes \p path from that table (after it was renamed into place or removed).
void unregisterTempFile(const std::string& path);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every registered temporary
/// file and then let the signal end the process as it would have (a shell sees 130, 143 and
/// 129). Idempotent. For programs (the CLI), not for libraries.
void installTempCleanupOnSignals();

/// The process ids a temporary's file name carries (".x.exr.tmp-12-3" → {12}; a temporary of a
/// temporary, "..x.exr.tmp-12-3.tmp-12-4", → {12, 12}); empty for a name that is not one.
std::vector<long> tempFileOwners(const std::string& fileName);

/// Removes the temporaries in folder \p dir whose owners no longer run, and returns how many.
/// Files of running processes (this one included) and files that are not temporaries are never
/// touched. A missing or unreadable folder is no error (nothing is removed).
size_t sweepAbandonedTemps(const std::string& dir);
/// sweepAbandonedTemps(\p dir) the first time this process asks for \p dir, so that writing a
/// thousand frames into one folder scans it once.
void sweepAbandonedTempsOnce(const std::string& dir);

}  // namespace envy
