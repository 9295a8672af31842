// The error of a clean-up that runs on the way out of a failure (deactivating an arm, stopping
// a servo program), kept beside the failure it follows instead of being dropped: the first
// failure's code stays, its message gains "; <what> failed too: <the clean-up's message>".
// Allocation-free (the message is truncated to the Status buffer as make_error does).
#pragma once

#include "cgrasp/lib/status.hpp"

namespace cgrasp::lib {

// failure unchanged when cleanup is ok (or failure itself is ok: nothing to add to).
[[nodiscard]] Status with_cleanup(const Status& failure, const char* what, const Status& cleanup) noexcept;

}  // namespace cgrasp::lib
