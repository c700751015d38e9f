#pragma once
// View > Display Proxy: how many vertices the view deforms and draws while a gizmo drags,
// a modal transform runs or playback plays (Automatic: DisplayProxy's size and threshold for
// the renderer; Off: always the full mesh). Remembered in the settings.

class QMenu;

namespace posemls::ui {

class Document;

/// Adds the submenu to `view` and applies the remembered choice to `document`.
void addDisplayProxyMenu(QMenu* view, Document& document);

}  // namespace posemls::ui
