<?xml version="1.0" encoding="UTF-8"?>
<!-- The .acm file type: installed as share/mime/packages/acumen.xml, so a file manager shows
     Acumen models with the Acumen icon and opens them with the IDE (acumen.desktop). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="text/x-acumen">
    <comment>Acumen model</comment>
    <sub-class-of type="text/plain"/>
    <icon name="acumen"/>
    <generic-icon name="text-x-generic"/>
    <glob pattern="*.acm"/>
  </mime-type>
</mime-info>
