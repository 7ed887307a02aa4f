# An application that already has its own Fast DDS participant and embeds the uwb-autocal
# localizer in it, printing tag fixes. Builds against an installed uwb_autocal:
#   cmake -S examples/embed_localizer -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.22)
project(embed_localizer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(uwb_autocal 0.1 REQUIRED)

add_executable(embed_localizer main.cpp)
target_link_libraries(embed_localizer PRIVATE uwb_autocal::localizer uwb_autocal::msgs)
