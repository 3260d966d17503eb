// jointdyn/core/memory.hpp: how freed heap memory is kept, for short runs.
#pragma once

namespace jointdyn {

//! Keep freed memory in the process for the next allocation instead of handing it back to the
//! kernel (glibc: mmap threshold 256 MiB, trim threshold 512 MiB; once per process, thread-safe;
//! nothing elsewhere). A large buffer freed and allocated again (a fit's per-sample buffers, one
//! start after another; the CSV text's pages for the fit) then costs no page faults, the dearest
//! part of a short run on a virtual machine. Peak memory is unchanged; memory freed after the
//! peak is not returned before exit.
void retain_freed_memory();

}  // namespace jointdyn
