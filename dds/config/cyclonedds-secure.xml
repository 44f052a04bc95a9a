<?xml version="1.0" encoding="UTF-8"?>
<!--
  adrc-hil: DDS Security for YOUR OWN tools (a C subscriber, ddsperf, a Python script on Cyclone):
  the same credentials the bench's programs take with `--dds-security DIR --dds-role ROLE`.
  A fragment: put it after the network configuration in CYCLONEDDS_URI (Cyclone merges them):

    scripts/dds-security init ~/bench-sec                 # once, on one machine (docs/dds.md)
    export ADRC_DDS_SECURITY=$HOME/bench-sec ADRC_DDS_ROLE=observer
    export CYCLONEDDS_URI="file://$PWD/dds/config/cyclonedds-lan.xml,file://$PWD/dds/config/cyclonedds-secure.xml"
    your-subscriber ...

  ADRC_DDS_SECURITY is the folder made by scripts/dds-security (or copied by its `export`
  command), ADRC_DDS_ROLE a folder of its roles/ (observer: reads every topic, publishes none;
  operator: may also publish AttitudeReference). Every participant the process creates then
  authenticates with that role's certificate, is allowed what its signed permissions say, and
  encrypts everything it sends (governance.p7s).

  The bench's own programs do not need this file: they set the same as participant QoS
  properties (dds.sec.*), which take precedence over it, and check the files first, so that a
  missing file, an expired certificate or a wrong signature is one clear line at start. A tool
  using this file gets Cyclone's own report instead: participant creation fails and Cyclone's
  log says why (add <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>
  to see it).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${ADRC_DDS_SECURITY}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${ADRC_DDS_SECURITY}/roles/${ADRC_DDS_ROLE:-observer}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${ADRC_DDS_SECURITY}/roles/${ADRC_DDS_ROLE:-observer}/key.pem</PrivateKey>
        <CRL>file:${ADRC_DDS_SECURITY}/crl.pem</CRL>
      </Authentication>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${ADRC_DDS_SECURITY}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${ADRC_DDS_SECURITY}/governance.p7s</Governance>
        <Permissions>file:${ADRC_DDS_SECURITY}/roles/${ADRC_DDS_ROLE:-observer}/permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
