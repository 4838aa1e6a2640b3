# The paper: its experiments as one table (experiments.h), the measures of the runs (analysis), the figures
# (gnuplot), the report (Markdown and HTML), `gso reproduce`, and the contact study. Built on campaign, run
# and store.
add_library(gso_paper STATIC
  analysis.cpp
  barrel_study.cpp
  figures.cpp
  report.cpp
  reproduce.cpp
  sphere_study.cpp
  studies.cpp
)
gso_module_headers(gso_paper paper ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_paper
  PUBLIC gso_store gso_core  # report.h takes a store::PaperSummary
  PRIVATE gso_campaign gso_run gso_scene fmt::fmt)

# The figures' shared gnuplot style (figure_style.gp) is built in, so gso draws the same figures from any working
# directory; editing the file reconfigures and rebuilds.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/figure_style.gp)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/figure_style.gp gso_figure_style)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
gso_raw_string(gso_figure_style_literal "${gso_figure_style}" gso_gp figure_style.gp)
gso_write_if_changed(${CMAKE_CURRENT_BINARY_DIR}/generated/paper/figure_style.h
  "// Generated from src/paper/figure_style.gp; do not edit.\n#pragma once\n\nnamespace gso::paper {\n\
inline constexpr const char* kFigureStyle = ${gso_figure_style_literal};\n}  // namespace gso::paper\n")
target_include_directories(gso_paper PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
