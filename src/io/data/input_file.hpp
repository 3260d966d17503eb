// jointdyn/io/data/input_file.hpp: every input file is read through here. A regular file is required
// where a file is meant (a folder, a device such as /dev/zero, a FIFO, a socket, a symbolic-link
// loop or a dangling link is an InputError naming what it is), and its size is bounded by a limit
// that an environment variable raises (README "Limits"):
//   data.csv: data file is a device, not a regular file
//   arm.urdf: URDF is 52428800 bytes, over the limit of 4194304 (raise it with JOINTDYN_MAX_CONFIG_BYTES)
#pragma once
#include <cstddef>
#include <string>

namespace jointdyn::io {

//! A limit: the environment variable's value when it is set to a positive whole number (a
//! suffix k, M or G multiplies by 2^10, 2^20, 2^30), else `fallback`.
size_t limit_from_env(const char* variable, size_t fallback);

//! Bytes of one CSV (records, results, baselines): JOINTDYN_MAX_CSV_BYTES, default 4 GiB.
size_t max_csv_bytes();
//! Bytes of one YAML config, manifest, FIT.yaml, truth file or URDF: JOINTDYN_MAX_CONFIG_BYTES,
//! default 4 MiB (yaml-cpp holds ~60x its input in memory, urdfdom ~20x; a config is a few KB).
size_t max_config_bytes();
//! Columns of one CSV header: JOINTDYN_MAX_CSV_COLUMNS, default 10 000.
size_t max_csv_columns();
//! Links of one URDF: JOINTDYN_MAX_URDF_LINKS, default 10 000 (urdfdom recurses per link).
size_t max_urdf_links();
//! Nesting depth of a YAML document (maps and lists): fixed at 64.
constexpr int kMaxYamlDepth = 64;

//! "" when `path` names a regular file (symbolic links followed), else what it is instead, as a
//! phrase: "does not exist", "is a directory, not a file", "is a device, not a regular file",
//! "is a FIFO (named pipe), not a regular file", "is a socket, not a regular file",
//! "is a symbolic-link loop", "is a dangling symbolic link", "cannot be read (permission denied)".
std::string regular_file_problem(const std::string& path);

//! The whole file's bytes. `what` names it in messages ("data file", "config file", "URDF");
//! InputError(path, what + " " + problem) when it is not a readable regular file, and when it
//! holds more than max_bytes (the message names `limit_variable`, the variable that raises it).
//! Opened without blocking (a FIFO never hangs the read), read to its end, never past the limit.
std::string read_input_file(const std::string& path, const std::string& what, size_t max_bytes,
                            const char* limit_variable);

}  // namespace jointdyn::io
