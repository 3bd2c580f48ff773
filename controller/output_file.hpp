#pragma once
//! Writing an output file (an export, an image, a trace, a log) so that it lands in a regular file
//! or nowhere. graspctl runs as root on lab machines, where a path may name /dev/null, a device
//! made with mknod, a named pipe another program reads or a symbolic link such as /dev/stdout:
//! renaming a temporary file over any of them would replace the node itself. So a path that is
//! not a regular file, or not yet a file in a folder that exists, is refused before any work and
//! never touched; a regular file is replaced whole (a temporary file beside it, flushed to disk,
//! then renamed over it), so that it holds either its old content or all of the new.

#include <atomic>
#include <filesystem>
#include <string>
#include <string_view>

namespace graspctl {

//! What an output holds: the name's ending it must have (".csv", ".json", ".png"; a log any).
enum class OutputFormat {
  kCsv,
  kJson,
  kPng,
  kLog,
};

//! ".csv", ".json", ".png", or "" for a log.
std::string_view output_extension(OutputFormat format) noexcept;

//! Empty when path may take an output of format: an existing regular file (not a symbolic link,
//! which the rename would replace), or a name not yet taken in an existing folder that this user
//! may write, ending in the format's extension (any case). Else a phrase that follows the path in
//! a message ("is a named pipe (FIFO), not a regular file; ..."). Touches no file.
std::string output_path_problem(const std::filesystem::path& path, OutputFormat format);

//! Throws ConfigError "ROLE PATH: PROBLEM" (role: the option, "--out") when output_path_problem
//! is not empty. Call it before any work.
void require_output_path(std::string_view role, const std::filesystem::path& path,
                         OutputFormat format);

//! While flag is set (not null), every write_output_file looks at it before its rename and, when
//! it is true (a signal came), throws StoppedError and writes nothing. Null: no such check.
void stop_outputs_on(const std::atomic<bool>* flag) noexcept;

//! Checks path again (require_output_path, role "output"), then writes content to a temporary
//! file beside it, flushes it to disk and renames it over path. Throws ConfigError for a path
//! that may not take the output and Error, naming the path and the cause, for a write that
//! fails; either way path is as it was and no temporary file is left.
void write_output_file(const std::filesystem::path& path, std::string_view content,
                       OutputFormat format);

}  // namespace graspctl
