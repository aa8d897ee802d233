<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>SSPQ</name>
  <description>Turns self-supporting shells, given as triangle meshes, into planar-quad glass panels: curvature analysis, conjugate direction fields, quad meshing and panel planarisation. Needs a compiled helper, which the workbench offers to build when activated (a C++17 compiler, CMake, Eigen, CGAL, OpenMesh and SuiteSparse must be installed; see the README). Tested on FreeCAD 0.20.2 with Python 3.11 (Debian 12).</description>
  <version>0.1.0</version>
  <date>2026-12-13</date>
  <maintainer email="">SSPQ developers</maintainer>
  <license file="LICENSE">GPL-3.0-or-later</license>
  <icon>resources/icons/SSPQWorkbench.svg</icon>
  <freecadmin>0.20.0</freecadmin>
  <pythonmin>3.11</pythonmin>
  <depend type="python">numpy</depend>
  <depend type="python">scipy</depend>
  <depend type="python">matplotlib</depend>

  <content>
    <workbench>
      <name>SSPQ</name>
      <classname>SSPQWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/SSPQWorkbench.svg</icon>
      <tag>architecture</tag>
      <tag>gridshell</tag>
      <tag>mesh</tag>
    </workbench>
  </content>
</package>
