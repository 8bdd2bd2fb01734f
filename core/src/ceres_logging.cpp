#include "escape/core/ceres_logging.hpp"

#include <glog/logging.h>

#include <mutex>

namespace escape {

void quiet_ceres_logging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (google::IsGoogleLoggingInitialized()) return;  // the host's logging, the host's choice
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
  });
}

}  // namespace escape
