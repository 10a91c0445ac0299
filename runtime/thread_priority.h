#pragma once
// Scheduling priority of the calling thread, for work that must yield to the frame path
// (monitoring, previews): on Linux each thread has its own nice value.

namespace aotrack::runtime {

// The frame path runs at the process's priority; these threads at a nice value this much higher.
constexpr int kBackgroundNice = 10;

// Raises the calling thread's nice value to `nice` (never lowers it: that needs privileges);
// false when the kernel refused.
bool lower_this_thread_priority(int nice = kBackgroundNice);

}  // namespace aotrack::runtime
