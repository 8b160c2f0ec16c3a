#!/usr/bin/env bash
# Installs Debian's `chromium` package for the viewer's browser test
# (tools/tests/viewer_browser.rs), unless a Chromium is already at /usr/bin/chromium.
set -euo pipefail
if [ -x /usr/bin/chromium ]; then
    exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then
    sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q chromium
