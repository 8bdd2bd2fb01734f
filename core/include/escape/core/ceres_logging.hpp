#pragma once
// Ceres reports through glog, whose messages (warnings about failed residual evaluations,
// with tables of the parameters) would reach the terminal of the command-line tool, of
// Python and of the studies: the library reports how a solve stopped in its own summaries
// instead. Every Ceres solve of the library calls quiet_ceres_logging() first.

namespace escape {

// Once per process: unless the host program has initialised glog itself (its settings are
// then left alone), messages below FATAL are dropped. Nothing is written to files either
// (glog is not initialised, so it opens none).
void quiet_ceres_logging();

}  // namespace escape
