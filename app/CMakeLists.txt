add_executable(codt main.cpp)
target_link_libraries(codt PRIVATE codt_lib CLI11::CLI11 spdlog::spdlog)
