#pragma once
// Holding back the signals whose handler removeTemporaryFilesOnSignal() installs.

#include <signal.h>

namespace lcl::io::internal {

/// Holds SIGINT, SIGTERM, SIGHUP and SIGPIPE back while alive: blocked in this thread, and
/// deferred by the handler when another thread receives one. A signal that arrived meanwhile
/// is delivered at its end.
class SignalsHeld {
 public:
  SignalsHeld();
  ~SignalsHeld();
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t previous_;
};

}  // namespace lcl::io::internal
