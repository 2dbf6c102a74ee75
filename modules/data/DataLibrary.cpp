// The translation unit of the shared Penumbra::Data library: its code is the modules' static
// libraries, linked whole (modules/CMakeLists.txt); this names the library's version.
#include "penumbra/data/Export.h"

extern "C" PENUMBRA_DATA_EXPORT const char* penumbraDataVersion() {
    return PENUMBRA_DATA_VERSION;
}
