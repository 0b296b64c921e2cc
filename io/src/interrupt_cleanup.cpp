#include "lcl/io/interrupt_cleanup.hpp"

#include "signals_held.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>
#include <mutex>

namespace lcl::io {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

/// One tracked path. `state` is kFree, kWriting (being filled or emptied) or kArmed; the
/// handler only reads armed slots, and a path is written before its slot is armed.
struct Slot {
  static constexpr int kFree = 0, kWriting = 1, kArmed = 2;
  std::atomic<int> state{kFree};
  bool directory = false;
  char path[4096] = {};
};

std::array<Slot, 64> g_slots;

extern "C" void removeAndReraise(int signal_number) {
  // Only async-signal-safe calls here. Files first, then the directories holding them.
  for (Slot& slot : g_slots) {
    if (slot.state.load(std::memory_order_acquire) == Slot::kArmed && !slot.directory) {
      ::unlink(slot.path);
    }
  }
  for (Slot& slot : g_slots) {
    if (slot.state.load(std::memory_order_acquire) == Slot::kArmed && slot.directory) {
      ::rmdir(slot.path);
    }
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

sigset_t heldSignals() {
  sigset_t set;
  sigemptyset(&set);
  for (int signal_number : kSignals) sigaddset(&set, signal_number);
  return set;
}

}  // namespace

void removeTemporaryFilesOnSignal() {
  static std::once_flag installed;
  std::call_once(installed, [] {
    for (int signal_number : kSignals) {
      struct sigaction current {};
      if (::sigaction(signal_number, nullptr, &current) != 0) continue;
      if (current.sa_handler == SIG_IGN) continue;  // e.g. nohup
      struct sigaction action {};
      action.sa_handler = removeAndReraise;
      sigemptyset(&action.sa_mask);
      for (int other : kSignals) sigaddset(&action.sa_mask, other);
      ::sigaction(signal_number, &action, nullptr);
    }
  });
}

namespace internal {

RemovedOnSignal::RemovedOnSignal(const std::string& path, bool directory) {
  if (path.size() >= sizeof(Slot::path)) return;
  for (std::size_t k = 0; k < g_slots.size(); ++k) {
    Slot& slot = g_slots[k];
    int expected = Slot::kFree;
    if (!slot.state.compare_exchange_strong(expected, Slot::kWriting)) continue;
    std::memcpy(slot.path, path.c_str(), path.size() + 1);
    slot.directory = directory;
    slot.state.store(Slot::kArmed, std::memory_order_release);
    slot_ = static_cast<int>(k);
    return;
  }
}

RemovedOnSignal::~RemovedOnSignal() {
  if (slot_ >= 0) g_slots[static_cast<std::size_t>(slot_)].state.store(Slot::kFree);
}

SignalsHeld::SignalsHeld() {
  const sigset_t held = heldSignals();
  ::pthread_sigmask(SIG_BLOCK, &held, &previous_);
}

SignalsHeld::~SignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }

}  // namespace internal
}  // namespace lcl::io
