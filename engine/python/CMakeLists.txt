# The Python module shs (pybind11 from Debian): build/python/shs.*.so, imported with
# PYTHONPATH=build/python. It links the engine statically (shs::tools, for shs.project), so it
# needs no library path; installed, it goes to Debian's dist-packages under the prefix.
pybind11_add_module(shs_python MODULE NO_EXTRAS module.cpp set.cpp density.cpp sampler.cpp)
target_link_libraries(shs_python PRIVATE shs::tools)
target_compile_definitions(shs_python PRIVATE SHS_VERSION="${PROJECT_VERSION}")
set_target_properties(shs_python PROPERTIES OUTPUT_NAME shs
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
install(TARGETS shs_python LIBRARY DESTINATION lib/python3/dist-packages)
