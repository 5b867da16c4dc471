# One library holding every module; a module is a folder under hgi/.
# Tests live beside the code as *_test.cc and are collected by tests/CMakeLists.txt.
file(GLOB_RECURSE HGI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hgi/*.cc)
list(FILTER HGI_SOURCES EXCLUDE REGEX ".*_test\\.cc$")

add_library(hgi ${HGI_SOURCES})
target_include_directories(hgi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(hgi SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(hgi PUBLIC ${OpenCV_LIBS} Eigen3::Eigen Ceres::ceres spdlog::spdlog
                                 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(hgi PUBLIC HGI_VERSION="${PROJECT_VERSION}")
hgi_set_warnings(hgi)
hgi_enable_torch(hgi ${CMAKE_CURRENT_SOURCE_DIR}/hgi/feature/superpoint_torch.cc)
hgi_apply_sanitizers(hgi)

file(GLOB HGI_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cc)
list(FILTER HGI_APP_SOURCES EXCLUDE REGEX ".*_test\\.cc$")
add_executable(hgi_slam ${HGI_APP_SOURCES})
target_link_libraries(hgi_slam PRIVATE hgi CLI11::CLI11)
target_include_directories(hgi_slam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
hgi_set_warnings(hgi_slam)
