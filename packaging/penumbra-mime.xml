<?xml version="1.0" encoding="UTF-8"?>
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-penumbra-project">
    <comment>Penumbra seismic interpretation project</comment>
    <sub-class-of type="application/json"/>
    <generic-icon name="penumbra"/>
    <glob pattern="*.penumbra"/>
  </mime-type>
</mime-info>
