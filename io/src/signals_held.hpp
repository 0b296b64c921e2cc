#pragma once
// Holding back the signals whose handler removeTemporaryFilesOnSignal() installs.

#include <signal.h>

namespace lcl::io::internal {

/// Holds SIGINT, SIGTERM and SIGHUP back in this thread while alive; one that arrives
/// meanwhile is delivered at its end.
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
