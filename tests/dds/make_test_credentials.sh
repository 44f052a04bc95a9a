#!/usr/bin/env bash
# make_test_credentials.sh SCRIPT OUT: the DDS Security credentials of the security tests, made
# at build time (tests/dds/CMakeLists.txt; OUT/stamp marks them complete):
#   OUT/main      scripts/dds-security init --topic-prefix 't*' (the tests' prefixes are
#                 t<pid>_<tag>), plus roles visitor (an operator, revoked) and expired (an
#                 operator whose certificate ended in 2020)
#   OUT/stolen    what a revoked visitor still has: its role and the CRL from before the revocation
#   OUT/revoked   main's files and the CRL that lists visitor, with visitor's role put back
#   OUT/tampered  main, with the observer's permissions.p7s edited after signing to let it
#                 publish AttitudeReference
#   OUT/foreign   main, with the observer's permissions granting that, signed by another CA
#   OUT/alien     main, with an operator certificate (same subject) issued by another CA
set -euo pipefail
script="$1" out="$2"
rm -rf "$out"
mkdir -p "$out"
"$script" init -q "$out/main" --topic-prefix 't*' --bench tests
"$script" add-role -q "$out/main" expired --as operator --valid-from 20200101000000Z --valid-until 20200102000000Z
"$script" add-role -q "$out/main" visitor --as operator

copy_public() {  # copy_public DEST: CA certificates, governance, CRL and the roles, no CA keys
  mkdir -p "$1"
  cp "$out"/main/*.pem "$out"/main/governance.* "$1/"
  cp -r "$out/main/roles" "$1/"
}
copy_public "$out/stolen"
"$script" revoke -q "$out/main" visitor

copy_public "$out/revoked"
cp -r "$out/stolen/roles/visitor" "$out/revoked/roles/"

grant_publish() {  # the observer grants itself publish AttitudeReference
  sed 's#<subscribe>#<publish><topics><topic>t*/AttitudeReference</topic></topics></publish><subscribe>#' "$1"
}
copy_public "$out/tampered"
p="$out/tampered/roles/observer/permissions.p7s"
grant_publish "$p" >"$p.new" && mv "$p.new" "$p"
grep -q 't\*/AttitudeReference</topic></topics></publish>' "$p"

copy_public "$out/foreign"
mkdir -p "$out/other"
openssl ecparam -name prime256v1 -genkey -noout -out "$out/other/ca_key.pem" 2>/dev/null
openssl req -new -x509 -sha256 -key "$out/other/ca_key.pem" -out "$out/other/ca.pem" -days 30 \
  -subj "/O=someone else/CN=another permissions CA" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,digitalSignature" 2>/dev/null
grant_publish "$out/main/roles/observer/permissions.xml" >"$out/other/permissions.xml"
openssl smime -sign -text -in "$out/other/permissions.xml" -out "$out/foreign/roles/observer/permissions.p7s" \
  -signer "$out/other/ca.pem" -inkey "$out/other/ca_key.pem"
copy_public "$out/alien"
a="$out/alien/roles/operator"
openssl ecparam -name prime256v1 -genkey -noout -out "$a/key.pem" 2>/dev/null
openssl req -new -key "$a/key.pem" -subj "/O=adrc-hil/OU=tests/CN=operator" -out "$out/other/op.csr" 2>/dev/null
openssl x509 -req -in "$out/other/op.csr" -CA "$out/other/ca.pem" -CAkey "$out/other/ca_key.pem" \
  -CAcreateserial -days 30 -out "$a/cert.pem" 2>/dev/null
touch "$out/stamp"
echo "test credentials in $out"
