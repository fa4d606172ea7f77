<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: GPL-3.0-or-later -->
<!-- The file types ReCoLab owns, installed as /usr/share/mime/packages/recolab.xml (shared-mime-info). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-recolab-run">
    <comment>ReCoLab run database</comment>
    <sub-class-of type="application/vnd.sqlite3"/>
    <icon name="recolab"/>
    <!-- An SQLite 3 file whose application id (header bytes 68-71) is "RCoL", as ReCoLab writes since 0.2.0. -->
    <magic priority="60">
      <match type="string" offset="0" value="SQLite format 3">
        <match type="string" offset="68" value="RCoL"/>
      </match>
    </magic>
    <glob pattern="*.recolab.db" weight="60"/>
  </mime-type>
  <mime-type type="application/x-recolab-experiment">
    <comment>ReCoLab experiment</comment>
    <sub-class-of type="application/json"/>
    <icon name="recolab"/>
    <!-- A JSON file that names its format: "format": "recolab-experiment". -->
    <magic priority="60">
      <match type="string" offset="0:16384" value="&quot;recolab-experiment&quot;"/>
    </magic>
    <glob pattern="*.recolab.json" weight="60"/>
  </mime-type>
</mime-info>
