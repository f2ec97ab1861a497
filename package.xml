<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>SARWorkbench</name>
  <description>Structure-aware resizing of furniture models: change Width, Depth and Height while
    rounded edges, legs and knobs keep their shape. Exact for solids (STEP out), fast for meshes,
    driven by spreadsheets and parameter sets.</description>
  <version>0.1.0</version>
  <date>2026-12-13</date>
  <maintainer email="sarworkbench@users.noreply.invalid">SARWorkbench developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <!-- No public repository of SARWorkbench is known (it has not been published), so no real
       address can be given here. The Addon Manager's metadata needs a repository url, so this is
       a placeholder on the reserved .invalid domain (RFC 2606: it never resolves), like the
       maintainer's address above; replace both when the project is published. There is no
       public bug tracker either (issues are kept with the project), hence no bugtracker url. -->
  <url type="repository" branch="main">https://sarworkbench.invalid/SARWorkbench</url>
  <icon>SARWorkbench/freecad/gui/icons/SARWorkbench.svg</icon>
  <tag>furniture</tag>
  <tag>resize</tag>
  <tag>mesh</tag>
  <content>
    <workbench>
      <name>SARWorkbench</name>
      <classname>SARWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>SARWorkbench/freecad/gui/icons/SARWorkbench.svg</icon>
      <freecadmin>0.20.0</freecadmin>
      <pythonmin>3.8</pythonmin>
      <depend type="python">numpy</depend>
    </workbench>
  </content>
</package>
