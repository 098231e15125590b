# Assembles the add-on package in the build tree and the installable zip:
#   ${CMAKE_BINARY_DIR}/addon/strata/                the package (Python files + _core)
#   ${CMAKE_BINARY_DIR}/blender_user_scripts/addons/strata -> that package (symlink),
#       so tests run Blender with BLENDER_USER_SCRIPTS pointing into the build tree
#   ${CMAKE_BINARY_DIR}/strata-addon.zip             Preferences > Add-ons > Install...
set(STRATA_ADDON_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/strata")
set(STRATA_ADDON_PACKAGE_DIR "${CMAKE_BINARY_DIR}/addon/strata")
set(STRATA_ADDON_ZIP "${CMAKE_BINARY_DIR}/strata-addon.zip")

file(GLOB_RECURSE addon_sources CONFIGURE_DEPENDS
  RELATIVE "${STRATA_ADDON_SOURCE_DIR}" "${STRATA_ADDON_SOURCE_DIR}/*.py")
list(FILTER addon_sources EXCLUDE REGEX "(^|/)__pycache__/")

set(addon_outputs)
set(addon_zip_members)
foreach(rel IN LISTS addon_sources)
  set(out "${STRATA_ADDON_PACKAGE_DIR}/${rel}")
  add_custom_command(OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${STRATA_ADDON_SOURCE_DIR}/${rel}" "${out}"
    DEPENDS "${STRATA_ADDON_SOURCE_DIR}/${rel}"
    COMMENT "Copying add-on file ${rel}"
    VERBATIM)
  list(APPEND addon_outputs "${out}")
  list(APPEND addon_zip_members "strata/${rel}")
endforeach()
add_custom_target(strata_addon ALL DEPENDS ${addon_outputs})
add_dependencies(strata_addon _core)

# Blender's user scripts folder for the build tree (BLENDER_USER_SCRIPTS replaces
# ~/.config/blender/3.4/scripts): addons/strata is the package itself.
set(user_scripts_addons "${CMAKE_BINARY_DIR}/blender_user_scripts/addons")
file(MAKE_DIRECTORY "${user_scripts_addons}" "${STRATA_ADDON_PACKAGE_DIR}")
if(NOT IS_SYMLINK "${user_scripts_addons}/strata")
  file(CREATE_LINK "${STRATA_ADDON_PACKAGE_DIR}" "${user_scripts_addons}/strata" SYMBOLIC)
endif()

# The zip lists its members explicitly so __pycache__ folders that Blender writes
# into the build-tree package never end up in it.
add_custom_command(OUTPUT "${STRATA_ADDON_ZIP}"
  COMMAND ${CMAKE_COMMAND} -E rm -f "${STRATA_ADDON_ZIP}"
  COMMAND ${CMAKE_COMMAND} -E tar cf "${STRATA_ADDON_ZIP}" --format=zip --
          ${addon_zip_members} "strata/$<TARGET_FILE_NAME:_core>"
  WORKING_DIRECTORY "${CMAKE_BINARY_DIR}/addon"
  DEPENDS ${addon_outputs} _core
  COMMENT "Packing ${STRATA_ADDON_ZIP}"
  VERBATIM)
add_custom_target(strata_addon_zip ALL DEPENDS "${STRATA_ADDON_ZIP}")
