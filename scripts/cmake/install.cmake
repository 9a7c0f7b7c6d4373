# install.cmake - how ambkit is installed and packaged; included at the end of the
# top-level CMakeLists.txt (after src/, which defines the ambkit target).
#   cmake --install build [--prefix DIR]    or    cpack -G DEB (in build/)
# bin/ambkit; lib/ambkit/ambkit-<module>.so (modules.cmake: install rules there);
# share/ambkit/samples (the sample rig and logs); share/doc/ambkit (README,
# docs/*.md); share/man/man1/ambkit.1.gz and ambkit-<command>.1.gz; the bash completion
# share/bash-completion/completions/ambkit. The binary opens nothing by a path relative
# to the working directory, and only its modules relative to itself (../lib/ambkit);
# its one fixed file is the system's DejaVu font.
include(GNUInstallDirs)

set(AMBKIT_SUMMARY "identify magnetic-bearing parameters, balance rotors, draw vibration plots")

# ambkit --version prints the project's one version number, project(VERSION).
configure_file(${PROJECT_SOURCE_DIR}/src/ambkit_version.h.in
  ${PROJECT_BINARY_DIR}/generated/ambkit_version.h @ONLY)
target_include_directories(ambkit PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_include_directories(ambkit_core PRIVATE ${PROJECT_BINARY_DIR}/generated)   # ambkit report names the version

# Man pages and bash completion, made at build time from what the built binary prints
# (`ambkit help`, `ambkit help <command>`): the help texts are their only source.
set(AMBKIT_DOCGEN ${PROJECT_SOURCE_DIR}/scripts/docgen)
set(AMBKIT_DOCGEN_OUT ${PROJECT_BINARY_DIR}/docgen)
add_custom_command(
  OUTPUT ${AMBKIT_DOCGEN_OUT}/completion/ambkit ${AMBKIT_DOCGEN_OUT}/man/ambkit.1
  COMMAND bash ${AMBKIT_DOCGEN}/gen-docs.sh $<TARGET_FILE:ambkit> ${AMBKIT_DOCGEN_OUT}
          ${AMBKIT_SUMMARY} ${CMAKE_INSTALL_FULL_DOCDIR} ${CMAKE_INSTALL_FULL_DATADIR}/ambkit/samples
  DEPENDS ambkit ${AMBKIT_DOCGEN}/gen-docs.sh ${AMBKIT_DOCGEN}/helptext.awk
  COMMENT "Man pages and bash completion from the help texts"
  VERBATIM)
add_custom_target(ambkit_docs ALL
  DEPENDS ${AMBKIT_DOCGEN_OUT}/completion/ambkit ${AMBKIT_DOCGEN_OUT}/man/ambkit.1)

install(TARGETS ambkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/samples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ambkit/samples
  FILES_MATCHING PATTERN "*.yaml" PATTERN "*.amb" PATTERN "*.csv" PATTERN "*.mat" PATTERN "*.md")
file(GLOB AMBKIT_USER_DOCS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${AMBKIT_USER_DOCS} DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${AMBKIT_DOCGEN_OUT}/completion/ambkit
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
# the pages name the install folders: the configured prefix becomes the one installed to
install(CODE "set(AMBKIT_MAN_SRC \"${AMBKIT_DOCGEN_OUT}/man\")
  set(AMBKIT_MAN_DIR \"${CMAKE_INSTALL_MANDIR}/man1\")
  set(AMBKIT_BUILD_PREFIX \"${CMAKE_INSTALL_PREFIX}\")")
install(SCRIPT ${CMAKE_CURRENT_LIST_DIR}/install-man.cmake)

# cpack -G DEB: ambkit_<version>-1_<arch>.deb, installing into /usr; Depends from
# dpkg-shlibdeps on the binary.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ambkit)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY ${AMBKIT_SUMMARY})
set(CPACK_PACKAGE_DESCRIPTION
  "ambkit is a workstation tool for rotor labs that run rotors on active magnetic
bearings. From a rig's logs (CSV, MATLAB .mat or its own .amb), or live from an
A/D board, it identifies the bearings' current gain ki and negative stiffness ks
from run-ups, computes influence-coefficient balancing corrections, and draws
orbit, waterfall, Bode, polar and Campbell pictures as PNG files.")
set(AMBKIT_PACKAGE_CONTACT "ambkit maintainers <ambkit@localhost>" CACHE STRING
  "Maintainer field of the .deb")
set(CPACK_PACKAGE_CONTACT ${AMBKIT_PACKAGE_CONTACT})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# plots use DejaVu Sans when it is there (else OpenCV's Hershey font)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS fonts-dejavu-core)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS bash-completion)
include(CPack)
