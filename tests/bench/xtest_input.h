#pragma once
// Real input for the window benchmark: mouse and key events made by the X server's XTEST
// extension (as xdotool makes them), so that they reach the window through the same path
// as a person's (the X queue, Qt's xcb reader and its motion compression), from a thread
// of their own so that they keep arriving while the GUI thread is busy. No Qt here: X11's
// macros collide with Qt's names.

#include <chrono>
#include <memory>
#include <string>

namespace posemls::bench {

class XTestInput {
 public:
  /// Connects to $DISPLAY; throws std::runtime_error without one or without XTEST.
  XTestInput();
  ~XTestInput();
  XTestInput(const XTestInput&) = delete;
  XTestInput& operator=(const XTestInput&) = delete;

  /// The pointer to screen pixel (x, y).
  void move(int x, int y);
  /// Mouse button 1 (left) down or up.
  void button(bool down);
  /// The key of X keysym name `keysym` ("r", "3", "Return", "space") down and up.
  void tap(const std::string& keysym);

 private:
  struct Connection;
  std::unique_ptr<Connection> connection_;
};

/// Nanoseconds on the steady clock: what input and frames are timed by.
inline long long steadyNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace posemls::bench
