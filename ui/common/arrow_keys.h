#pragma once
// A focused combo box keeps its arrow keys: the timeline's transport and the window hold
// Up, Down, Home and End as shortcuts (next key, first frame, ...), which Qt would fire
// before the box saw the key. keepArrowKeys() makes the box claim them while it has focus.

class QWidget;

namespace posemls::ui {

/// Installs the filter on `widget` (owned by it).
void keepArrowKeys(QWidget* widget);

}  // namespace posemls::ui
