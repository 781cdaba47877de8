# glTF export: our own read-back (unit), then real consumers on exports the tests write with p2m:
# the Khronos glTF-Validator (node + the npm package .ci/deps installs here) and Blender's importer.
p2m_add_unit_tests(p2m_gltf_export_tests SOURCES gltf_export_test.cpp LIBS p2m_engine)
target_include_directories(p2m_gltf_export_tests SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
