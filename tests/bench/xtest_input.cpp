#include "xtest_input.h"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>

#include <stdexcept>

namespace posemls::bench {

struct XTestInput::Connection {
  Display* display = nullptr;
};

XTestInput::XTestInput() : connection_(std::make_unique<Connection>()) {
  connection_->display = XOpenDisplay(nullptr);
  if (!connection_->display) throw std::runtime_error("XTestInput: cannot open the X display ($DISPLAY)");
  int event = 0, error = 0, major = 0, minor = 0;
  if (!XTestQueryExtension(connection_->display, &event, &error, &major, &minor)) {
    XCloseDisplay(connection_->display);
    throw std::runtime_error("XTestInput: the X server has no XTEST extension");
  }
}

XTestInput::~XTestInput() { XCloseDisplay(connection_->display); }

void XTestInput::move(int x, int y) {
  XTestFakeMotionEvent(connection_->display, -1, x, y, CurrentTime);
  XFlush(connection_->display);
}

void XTestInput::button(bool down) {
  XTestFakeButtonEvent(connection_->display, 1, down ? True : False, CurrentTime);
  XFlush(connection_->display);
}

void XTestInput::tap(const std::string& keysym) {
  const KeySym sym = XStringToKeysym(keysym.c_str());
  const KeyCode code = sym == NoSymbol ? 0 : XKeysymToKeycode(connection_->display, sym);
  if (code == 0) throw std::runtime_error("XTestInput: no key for '" + keysym + "'");
  XTestFakeKeyEvent(connection_->display, code, True, CurrentTime);
  XTestFakeKeyEvent(connection_->display, code, False, CurrentTime);
  XFlush(connection_->display);
}

}  // namespace posemls::bench
