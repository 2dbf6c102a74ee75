# One library target per domain; none of them links a widget toolkit.
add_subdirectory(core)
add_subdirectory(volume)
add_subdirectory(survey)
add_subdirectory(seismic)
add_subdirectory(horizons)
add_subdirectory(synthetic)
add_subdirectory(tf)
add_subdirectory(project)
