# A plugin built OUTSIDE the inklearn source tree, against the exported package:
#   cmake -S . -B build -Dinklearn_DIR=<inklearn build>/core   (or an install prefix)
#   cmake --build build
# then drop build/inklearn_plugin_kmeans.so into a folder on INKLEARN_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.25)
project(inklearn_kmeans_plugin LANGUAGES CXX)
find_package(inklearn REQUIRED)
inklearn_add_plugin(kmeans SOURCES src/kmeans.cpp)
