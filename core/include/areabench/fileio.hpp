#pragma once
// The one writer and the one whole-file reader of areabench (README "Output files and input files").
//
// Output-path policy, for every file areabench writes (instances, exports, TL lines and grids,
// policies, tracks, reports, the OMPL database, the TL Jacobian cache):
//  - a missing path or a regular file is written to a temporary file in the same folder
//    (mode 0666 & ~umask), fsync'd and renamed over the path: a reader sees the old file or the
//    new one, never half of one;
//  - a symbolic link is refused, naming where it points (write to the target instead): renaming
//    over it would replace the link, writing through it would write somewhere the name hides;
//  - a folder, character or block device (/dev/null, /dev/full), FIFO or socket is refused,
//    naming the kind: renaming over it would replace it with a regular file;
//  - the folder of the path must exist (it is not created).
// Refusals and write failures (ENOSPC, EFBIG under `ulimit -f`, EACCES, ...) are InputError
// (exit 2) naming the path, the option (`label`) and the errno of the call that failed; the path
// is untouched and the temporary removed.
//
// Input files read whole are regular files (after symlinks) of at most Limits::max_input_mb
// (AREABENCH_MAX_INPUT_MB, default 256): a device, FIFO, socket or folder is refused at open,
// in milliseconds, a larger file from its size.
#include <string>
#include <string_view>

namespace areabench {

// "a regular file", "a symbolic link", "a folder", "a character device", ... of lstat(path);
// "" when nothing is there. Never throws.
std::string path_kind(const std::string& path);

// Throws InputError(path, label, ...) unless `path` may be written by the policy above.
void check_output_path(const std::string& path, const std::string& label);

// An output file being written: the temporary is created by the constructor (after
// check_output_path), commit() fsyncs and renames it over the path (re-checking the path first),
// the destructor removes an uncommitted temporary. For writers that fill the temporary themselves
// (SQLite opens temp_path()).
class AtomicOutput {
 public:
  AtomicOutput(std::string path, std::string label);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::string& temp_path() const { return tmp_; }
  const std::string& path() const { return path_; }
  void write(std::string_view bytes);  // all of it, or InputError naming errno
  void commit();

 private:
  [[noreturn]] void fail(const std::string& what, int err);
  std::string path_, label_, tmp_;
  int fd_ = -1;
  bool done_ = false;
};

// write_file_atomic(path, text, label): AtomicOutput, write, commit.
void write_file_atomic(const std::string& path, std::string_view bytes, const std::string& label = "(output file)");

// The whole of an input file by the policy above; InputError(label, "(file)", ...) otherwise
// (label: the file as named in errors, usually the path).
std::string read_input_file(const std::string& path, const std::string& label);

// A folder areabench creates for itself (the report folder, the TL cache): refused
// (InputError(path, label, ...)) when the path is something else than a folder or when its parent
// folder does not exist; created when missing (one level). True when it was created.
bool ensure_folder(const std::string& path, const std::string& label);

}  // namespace areabench
