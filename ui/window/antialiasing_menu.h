#pragma once
// View > Antialiasing: multisampling Automatic (off on a software rasteriser, where it
// costs two thirds of a frame), On or Off. Read when PoseMLS starts (a view's samples are
// fixed when it is made), so a change says it takes effect at the next start.

class QMenu;

namespace posemls::ui {

/// Adds the submenu to `view`, showing the remembered choice.
void addAntialiasingMenu(QMenu* view);

}  // namespace posemls::ui
