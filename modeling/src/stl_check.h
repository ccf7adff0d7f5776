#pragma once
// The structure of an STL file checked before assimp reads it (mesh_import.cpp). assimp 5.2
// (Debian 12) reads ASCII STL leniently: a token that is not a number reads as 0 and the parse goes
// on from it, a facet of 2 or 4 vertices is a warning, and a truncated file ends in "Invalid
// number of vertices" with no line to look at. So the file is walked first, with STL's own rules:
//  - binary: exactly 84 + 50·N bytes for the N triangles its header declares (assimp decides by
//    that size); nothing more is checked here, check_coordinates does the values;
//  - ASCII, from "solid": one or more solids, each `solid [name]`, facets of
//    `facet normal x y z / outer loop / vertex x y z (three times) / endloop / endfacet`, then
//    `endsolid [name]` (which may be missing at the very end, as some exporters leave it);
//    every number a whole token that parses as a number (the coordinates' range is
//    check_coordinates' to refuse, with its own message), and at least one facet.
// Files that neither are named .stl nor start with "solid" pass. Errors name the file and line.
#include <string>

namespace mock3d::modeling::detail {

void check_stl_structure(const std::string& path);

}  // namespace mock3d::modeling::detail
