<?xml version="1.0"?>
<package format="2"><name>mesh_bot</name><version>0.0.0</version><description>passo test robot</description><maintainer email='x@example.com'>passo</maintainer><license>BSD</license></package>
