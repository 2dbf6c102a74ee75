// The translation unit of the shared Penumbra::Render library: its code is the static renderer
// libraries, linked whole (renderer/CMakeLists.txt); this names the library's version.
#include "penumbra/render/Export.h"

extern "C" PENUMBRA_RENDER_EXPORT const char* penumbraRenderVersion() {
    return PENUMBRA_RENDER_VERSION;
}
