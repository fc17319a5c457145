<?xml version="1.0"?>
<package format="2">
  <name>partgrasp_drake</name>
  <version>0.1.0</version>
  <description>
    Models of partgrasp_drake: a Schunk-WSG-50-style parallel gripper, a table,
    and the objects of the proof of concept and of the novel-object set.
    Load them as package://partgrasp_drake/... after
    partgrasp_drake.models.add_package(parser).
  </description>
  <maintainer email="partgrasp@example.com">partgrasp_drake developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
