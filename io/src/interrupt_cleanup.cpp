#include "lcl/io/interrupt_cleanup.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>
#include <mutex>

#include "signals_held.hpp"

namespace lcl::io {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

/// One tracked path. `state` is kFree, kWriting (being filled) or kArmed; `generation` grows
/// each time the slot is armed. The handler copies an armed slot's path and uses the copy only
/// if the slot is still armed with the same generation, so a slot freed and filled again by
/// another thread meanwhile is skipped.
struct Slot {
  static constexpr int kFree = 0, kWriting = 1, kArmed = 2;
  std::atomic<int> state{kFree};
  std::atomic<unsigned> generation{0};
  bool directory = false;
  char path[4096] = {};
};

std::array<Slot, 64> g_slots;
std::atomic<int> g_commits_in_progress{0};  // SignalsHeld alive, in any thread
std::atomic<int> g_deferred_signal{0};

/// Applies `remove` (unlink or rmdir) to the armed slots of the kind `directories`.
void removeArmed(bool directories) {
  char path[sizeof(Slot::path)];
  for (Slot& slot : g_slots) {
    if (slot.state.load(std::memory_order_acquire) != Slot::kArmed) continue;
    const unsigned generation = slot.generation.load(std::memory_order_acquire);
    if (slot.directory != directories) continue;
    std::size_t n = 0;  // a plain copy: memcpy is not on the async-signal-safe list
    for (; n + 1 < sizeof(path) && slot.path[n] != '\0'; ++n) path[n] = slot.path[n];
    path[n] = '\0';
    if (slot.state.load(std::memory_order_acquire) != Slot::kArmed ||
        slot.generation.load(std::memory_order_acquire) != generation) {
      continue;
    }
    if (directories) {
      ::rmdir(path);
    } else {
      ::unlink(path);
    }
  }
}

extern "C" void removeAndReraise(int signal_number) {
  // A commit in another thread finishes its moves first (~SignalsHeld raises the signal).
  if (g_commits_in_progress.load() > 0) {
    g_deferred_signal.store(signal_number);
    // A commit that ended meanwhile, without seeing it, leaves it to be delivered here.
    if (g_commits_in_progress.load() > 0 || g_deferred_signal.exchange(0) == 0) return;
  }
  removeArmed(false);  // the files, then the directories holding them
  removeArmed(true);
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
      if (current.sa_handler == SIG_IGN) continue;  // e.g. nohup, or SIGPIPE ignored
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
    slot.generation.fetch_add(1, std::memory_order_acq_rel);
    slot.state.store(Slot::kArmed, std::memory_order_release);
    slot_ = static_cast<int>(k);
    return;
  }
}

RemovedOnSignal::~RemovedOnSignal() {
  if (slot_ >= 0) g_slots[static_cast<std::size_t>(slot_)].state.store(Slot::kFree);
}

SignalsHeld::SignalsHeld() {
  g_commits_in_progress.fetch_add(1);
  const sigset_t held = heldSignals();
  ::pthread_sigmask(SIG_BLOCK, &held, &previous_);
}

SignalsHeld::~SignalsHeld() {
  ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr);  // one held in this thread comes now
  if (g_commits_in_progress.fetch_sub(1) == 1) {
    const int deferred = g_deferred_signal.exchange(0);
    if (deferred != 0) ::raise(deferred);
  }
}

}  // namespace internal
}  // namespace lcl::io
