#pragma once
//! Checks a command's files before any work: every output lands in a regular file or a new one
//! (controller/output_file.hpp), and none lands on an input: an export written over the database
//! it reads would replace every stored trial (the write renames a temporary file over the target).

#include <filesystem>
#include <string>
#include <vector>

#include "controller/output_file.hpp"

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
  std::filesystem::path path;                //!< empty: not given (skipped)
  OutputFormat format = OutputFormat::kLog;  //!< an output's: the name's ending it needs
};

//! True when a and b name the same file: by device and inode where both exist (hard links and
//! symbolic links included), else by their canonical paths.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

//! Throws ConfigError, naming the role and the path, when an output may not take its format
//! (require_output_path: a device, a pipe, a link, a folder, a missing folder, a wrong ending),
//! and, naming both roles and the paths, when an output is an input, a database, a database's
//! -wal, -shm or -journal file, or another output. Call it before any work; it touches no file.
void check_command_files(const std::vector<CommandFile>& files);

}  // namespace graspctl
