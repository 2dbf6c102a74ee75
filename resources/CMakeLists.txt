# Application resources: the icon (compiled into the executable through penumbra.qrc, and
# installed by packaging/ for the desktop entry).
set(PENUMBRA_ICON_SVG "${CMAKE_CURRENT_SOURCE_DIR}/icons/penumbra.svg" CACHE INTERNAL "Penumbra's SVG icon")
set(PENUMBRA_RESOURCES_QRC "${CMAKE_CURRENT_SOURCE_DIR}/penumbra.qrc" CACHE INTERNAL "Penumbra's Qt resources")
