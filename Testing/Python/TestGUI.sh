#!/usr/bin/env bash
# Start the real ParaView GUI under Xvfb with the plugin, run the one-click filter on a volume
# and save a screenshot of the whole window. Without Xvfb or ImageMagick: skipped (exit 77,
# which ctest reports as "Skipped", not as passed), or failed when MM_REQUIRE_ALL_TESTS=1 (CI
# sets it: scripts/setup.sh installs both, so a missing one there is an error).
set -u
PLUGIN_DIR=$1
OUT=$2
if ! command -v xvfb-run >/dev/null 2>&1 || ! command -v import >/dev/null 2>&1; then
  if [ "${MM_REQUIRE_ALL_TESTS:-0}" = 1 ]; then
    echo "FAIL: xvfb-run or ImageMagick import missing (MM_REQUIRE_ALL_TESTS=1)"; exit 1
  fi
  echo "SKIP: xvfb-run or ImageMagick import missing"; exit 77
fi
HERE=$(cd "$(dirname "$0")" && pwd)
rm -f "$OUT"
cat > /tmp/mm_gui_$$.sh <<EOS
paraview --plugin-search-paths="$PLUGIN_DIR" --plugins=MultiMaterialMeshing --script="$HERE/gui_script.py" &
PV=\$!
for i in \$(seq 1 120); do [ -f /tmp/mm_gui_ready ] && break; sleep 1; done
sleep 3
import -window root "$OUT"
kill \$PV
EOS
rm -f /tmp/mm_gui_ready
# A private settings folder: no welcome dialog (it is modal and would block the script).
CFG=$(mktemp -d)
mkdir -p "$CFG/ParaView"
for ini in ParaView5.11.0.ini ParaView5.11.ini ParaView.ini; do
  printf '[General]\nGeneralSettings.ShowWelcomeDialog=false\n' > "$CFG/ParaView/$ini"
done
export XDG_CONFIG_HOME="$CFG"
export MM_TEST_DIR="$HERE"
export MM_PYTHONPATH="${3:-}"
timeout 300 xvfb-run -a -s '-screen 0 1400x900x24' bash /tmp/mm_gui_$$.sh
rm -f /tmp/mm_gui_$$.sh
rm -rf "$CFG"
[ -s "$OUT" ] || { echo "no screenshot"; exit 1; }
# The script ran to its end (mesh shown and rendered), and the window shows a coloured mesh:
# the screenshot has many distinct colours (an empty view or a blocked dialog has a few).
[ -f /tmp/mm_gui_ready ] || { echo "the GUI script did not finish"; exit 1; }
# What the script checked in the real window: the plugin's reader opened the atlas, one block and
# one legend annotation per material, named from the atlas's table.
cat /tmp/mm_gui_ready
if [ -f /usr/share/mricron/templates/aal.nii.gz ]; then
  grep -q '^reader MultiMaterialLabelReader$' /tmp/mm_gui_ready || { echo "not opened by the plugin's reader"; exit 1; }
  grep -q '^blocks 116$' /tmp/mm_gui_ready || { echo "expected 116 blocks"; exit 1; }
  grep -q '^annotations 116$' /tmp/mm_gui_ready || { echo "expected 116 legend annotations"; exit 1; }
  grep -q '^names Precentral_L Precentral_R Frontal_Sup_L Frontal_Sup_R$' /tmp/mm_gui_ready || { echo "legend names are not the table's"; exit 1; }
fi
COLOURS=$(identify -format %k "$OUT")
[ "$COLOURS" -ge 1000 ] || { echo "screenshot has $COLOURS colours: no mesh shown?"; exit 1; }
echo "screenshot: $OUT ($COLOURS colours)"
