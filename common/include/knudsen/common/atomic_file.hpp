#pragma once
// Output that is either complete or absent: write to a temporary file beside the target, then
// rename it over the target on commit(). If the writer is destroyed without commit() (an error was
// thrown half-way), the temporary file is removed and the target is left untouched.

#include <filesystem>
#include <fstream>

namespace knudsen {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target,
                      std::ios::openmode mode = std::ios::out | std::ios::trunc);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ofstream& stream() { return stream_; }
  const std::filesystem::path& temporary_path() const { return temporary_; }
  // Flush, check that every write succeeded, sync to disk and rename onto the target.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

// Rename `temporary` onto `target` after syncing it (for files written by a library such as HDF5
// that opens the path itself). Throws InputError naming the target on failure.
void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target);

// A temporary path in the same directory as `target` (same file system, so rename is atomic).
std::filesystem::path temporary_path_for(const std::filesystem::path& target);

}  // namespace knudsen
