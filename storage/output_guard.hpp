#pragma once
//! Keeps a command's outputs off its inputs: an export written over the database it reads would
//! replace every stored trial (the write renames a temporary file over the target).

#include <filesystem>
#include <string>
#include <vector>

namespace graspctl {

//! A file a command touches, with the name a message calls it by ("--out", "the database").
struct CommandFile {
  enum class Kind {
    kInput,     //!< read only
    kDatabase,  //!< an SQLite database: its -wal, -shm and -journal files are protected too
    kOutput,    //!< written (or replaced)
  };
  Kind kind = Kind::kInput;
  std::string role;
  std::filesystem::path path;  //!< empty: not given (skipped)
};

//! True when a and b name the same file: by device and inode where both exist (hard links and
//! symbolic links included), else by their canonical paths.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

//! Throws ConfigError, naming both roles and the paths, when an output is an input, a database,
//! a database's -wal, -shm or -journal file, or another output. Call it before anything is
//! written; it touches no file.
void refuse_outputs_over_inputs(const std::vector<CommandFile>& files);

}  // namespace graspctl
