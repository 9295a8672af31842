#include "cgrasp/lib/cleanup_status.hpp"

namespace cgrasp::lib {

Status with_cleanup(const Status& failure, const char* what, const Status& cleanup) noexcept {
  if (failure.ok() || cleanup.ok()) return failure;
  return make_error(failure.code(), "%.*s; %s failed too: %.*s", static_cast<int>(failure.message().size()),
                    failure.message().data(), what, static_cast<int>(cleanup.message().size()),
                    cleanup.message().data());
}

}  // namespace cgrasp::lib
