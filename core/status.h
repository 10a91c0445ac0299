#pragma once
// Status: a Result without a value, for operations that either succeed or fail with a message
// (writing a file, closing a writer).

#include "core/result.h"

namespace aotrack::core {

struct Ok {};
using Status = Result<Ok>;

inline Status ok_status() { return Ok{}; }

}  // namespace aotrack::core
