# Install rules and the Debian package (CPack). Every path is relative to the install prefix,
# so `cmake --install build --prefix DIR`, `DESTDIR=... cmake --install build` and the .deb
# (prefix /usr) all give the same layout:
#   bin/acumen, bin/acumen-cli               the IDE and the command line
#   libexec/acumen/acumen-cli-render         `acumen-cli render` (the only part linking OSG)
#   libexec/acumen/acumen-cli-plot           `acumen-cli sweep --plot` (Qt Charts, offscreen)
#   share/acumen/examples, share/acumen/help the example models and the help pages
#   share/applications/acumen.desktop        the desktop entry (opens .acm files)
#   share/mime/packages/acumen.xml           the text/x-acumen type for *.acm
#   share/icons/hicolor/64x64/apps/acumen.png, share/man/man1/*.1.gz, share/doc/acumen/
# The installed programs find the examples from their own location (bin/../share/acumen), not
# from the source tree.
include(GNUInstallDirs)

install(TARGETS acumen-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET acumen-cli-render)
  install(TARGETS acumen-cli-render RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/acumen)
endif()
if(TARGET acumen)
  install(TARGETS acumen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(TARGET acumen-cli-plot)
  install(TARGETS acumen-cli-plot RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/acumen)
endif()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/acumen/examples)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/help/ DESTINATION ${CMAKE_INSTALL_DATADIR}/acumen/help)
install(FILES acumen.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES acumen-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME acumen.xml)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/acumen.png
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/64x64/apps)

# Man pages: the version and the installed paths filled in, compressed as Debian wants them.
foreach(page acumen-cli.1 acumen.1)
  configure_file(${page} ${CMAKE_CURRENT_BINARY_DIR}/${page} @ONLY)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${page}.gz
                     COMMAND gzip -9nfk ${CMAKE_CURRENT_BINARY_DIR}/${page}
                     DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/${page})
  list(APPEND ACUMEN_MAN_PAGES ${CMAKE_CURRENT_BINARY_DIR}/${page}.gz)
endforeach()
add_custom_target(acumen_man_pages ALL DEPENDS ${ACUMEN_MAN_PAGES})
install(FILES ${ACUMEN_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# Debian keeps the licence as share/doc/PACKAGE/copyright.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/acumen RENAME copyright)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/acumen)

# --- the .deb: cpack -G DEB (in the build folder) -> acumen_VERSION_ARCH.deb -------------------
set(CPACK_PACKAGE_NAME acumen)
set(CPACK_PACKAGE_VENDOR "Acumen in C++")
set(CPACK_PACKAGE_CONTACT "Acumen in C++ developers <acumen@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "modelling and simulation of cyber-physical systems (Acumen)")
set(CPACK_PACKAGE_DESCRIPTION
    "Acumen is a small language for modelling and simulating cyber-physical systems: physics\n"
    "(equations) mixed with computation (discrete resets, modes, objects). This package has the\n"
    "IDE (editor, plots, table, 3D playback), the command line acumen-cli (check, run, render,\n"
    "derive) and the example models.")
set(CPACK_PACKAGE_HOMEPAGE_URL "https://www.acumen-language.org/")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# dpkg-shlibdeps (dpkg-dev) turns the linked shared libraries into Debian package
# dependencies (Qt 6, OpenSceneGraph, OSMesa, SUNDIALS, asmjit, ...): nothing hand-listed to
# go stale. The mime and desktop databases are refreshed by those packages' dpkg triggers.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "shared-mime-info")
# ffmpeg only for `render --video`; xvfb for headless IDE screenshots.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "ffmpeg, desktop-file-utils")
include(CPack)
