# acumen_plot: the sweep's summary chart (Qt Charts), shared by the IDE's Sweep dialog and the
# helper acumen-cli-plot that `acumen-cli sweep --plot` runs (so acumen-cli never loads Qt).
add_library(acumen_plot STATIC sweep_charts.cpp sweep_charts.h)
acumen_set_warnings(acumen_plot)
target_include_directories(acumen_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(acumen_plot PUBLIC Qt6::Charts Qt6::Widgets PRIVATE nlohmann_json::nlohmann_json)

add_executable(acumen-cli-plot plot_main.cpp)
acumen_set_warnings(acumen-cli-plot)
target_link_libraries(acumen-cli-plot PRIVATE acumen_plot Qt6::Gui)
# Building acumen-cli builds its plotter too, so `sweep --plot` works in the build tree.
add_dependencies(acumen-cli acumen-cli-plot)
# Beside acumen-cli in the build tree, where findHelper looks first (app/cli/command.h).
set_target_properties(acumen-cli-plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app/cli)
