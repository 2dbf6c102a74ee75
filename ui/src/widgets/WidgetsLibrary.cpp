// The translation unit of the shared Penumbra::Widgets library: its code is the workspace's
// static libraries, linked whole (ui/CMakeLists.txt); this names the library's version.
#include "penumbra/ui/Export.h"

extern "C" PENUMBRA_WIDGETS_EXPORT const char* penumbraWidgetsVersion() {
    return PENUMBRA_WIDGETS_VERSION;
}
