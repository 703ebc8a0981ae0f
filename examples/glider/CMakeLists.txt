# examples/glider - a user's own project: two glider models generated, checked and analysed with an
# installed aerolin (find_package). Configure with -DCMAKE_PREFIX_PATH=<aerolin prefix> if aerolin is
# not installed under a default prefix.
cmake_minimum_required(VERSION 3.20)
project(glider_example VERSION 1.0 LANGUAGES C)

find_package(aerolin 0.1 REQUIRED)

# The target names (sailplane, sailplane_tab) need not be the models' names (glider, glider_tab):
# the name is read from each file's `model` statement (NAME <name> would give it). glider_tab.aero
# reads glider_cd.csv; the generator's depfile tells the build, so it needs no DATA argument.
aerolin_add_model(sailplane MODEL glider.aero)
aerolin_add_model(sailplane_tab MODEL glider_tab.aero)

add_executable(glide glide.c)
target_link_libraries(glide PRIVATE sailplane_model sailplane_tab_model aerolin::aerolin_rt)
