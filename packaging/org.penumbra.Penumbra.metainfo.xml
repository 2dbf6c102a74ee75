<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.penumbra.Penumbra</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>Penumbra</name>
  <summary>Interpret 3D seismic surveys with directional-occlusion rendering</summary>
  <description>
    <p>
      Penumbra loads 3D post-stack seismic surveys from SEG-Y, lets geoscientists move through
      them on inline, crossline and time slices, pick and auto-track horizons, and shows the whole
      volume in a 3D view rendered with directional occlusion, a soft ambient shadowing that
      reveals faults, channels and folds in dense, noisy data.
    </p>
  </description>
  <launchable type="desktop-id">penumbra.desktop</launchable>
  <url type="homepage">https://penumbra.example.org</url>
  <developer_name>The Penumbra developers</developer_name>
  <provides>
    <binary>penumbra</binary>
    <mediatype>application/x-penumbra-project</mediatype>
  </provides>
  <categories>
    <category>Science</category>
    <category>Geoscience</category>
  </categories>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-14"/>
  </releases>
</component>
