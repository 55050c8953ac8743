<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hifes</name>
  <version>0.2.0</version>
  <description>Learning a task from demonstration while the watched objects disappear (Hi-Fes): state variables, knowledge K1-K5, events, goals and usages as PDDL, a minimum-action planner and IK for the Aero arm. Header-only C++17.</description>
  <maintainer email="hifes@example.org">hifes developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>eigen</depend>
  <test_depend>catch2</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
