#!/bin/bash
# One study of 3 participants x 2 conditions, exported and read back with the tools' own code
# (pandas, bids-validator, pympi, BORIS's checks). Usage: benchmarks/study_3x2.sh [DIR]
# (default: a new temporary folder). Run from the repository root with the venv on PATH:
#   PATH=$PWD/.venv/bin:$PATH bash benchmarks/study_3x2.sh
set -e
REPO=$(cd "$(dirname "$0")/.." && pwd)
D=${1:-$(mktemp -d)}; mkdir -p "$D"; cd "$D" && rm -rf logs out && mkdir -p out
echo "study in $D"
Y="python -m yolo_robot.apps.cli"
seed=40
for p in P01 P02 P03; do
  sc=football; [ $p = P02 ] && sc=taps
  for c in lively calm; do
    seed=$((seed+1)); ch=exuberant; [ $c = calm ] && ch=aloof
    $Y simulate -q -c $ch --scenario $sc --seed $seed --participant $p --condition $c \
       --experimenter E1 --study-mode --study "$REPO/examples/study.toml" --log-dir logs | tail -1
  done
done
LOGS=$(ls logs/*/*.jsonl)
for l in $LOGS; do $Y replay $l --rerun | tail -1; done
$Y export $LOGS --to csv --combined --out out/study.csv
$Y export $LOGS --to bids --out out/bids | wc -l
if [ -x "$REPO/node_modules/.bin/bids-validator" ]; then
  "$REPO/node_modules/.bin/bids-validator" out/bids || true   # the official validator
else
  echo "bids-validator (npm) not installed: run npm ci in $REPO"
fi
$Y export $LOGS --to elan --out out/elan | wc -l
$Y export $LOGS --to boris --out out/boris | wc -l
$Y report $LOGS --out out/report
$Y share $LOGS --out out/shared
if [ -x "$REPO/node_modules/.bin/bids-validator" ]; then
  "$REPO/node_modules/.bin/bids-validator" out/shared/bids | grep -E "compatible|ERR|WARN" || true
fi
echo "dates or clock times in the shared copy: $(grep -rEc '[0-9]{4}-[0-9]{2}-[0-9]{2}|[0-9]{2}:[0-9]{2}' out/shared | awk -F: '{s+=$2} END {print s+0}')"
$Y shapes classify $(echo $LOGS | cut -d' ' -f1) --from-log | tail -1
python - <<'PY'
import json, glob, xml.etree.ElementTree as ET
from pathlib import Path
import pandas as pd
from bids_validator import BIDSValidator
from pympi.Elan import Eaf
from yolo_robot.research.boris import boris_open_checks
from yolo_robot.research.elan import check_eaf
df = pd.read_csv("out/study.csv", dtype={"participant": str, "session": str, "seed": str})
print("CSV (pandas):", len(df), "rows,", df["session"].nunique(), "sessions,",
      df.groupby("condition")["participant"].nunique().to_dict(), "participants per condition;",
      "touch rows without phase inside the story:",
      int(df[(df.tier == "touch") & df.phase.isna()].shape[0]), "(the 6 first touches start the story)")
cr = df[df.role == "creativity"]
print("  creativity rows:", len(cr), "with shape:", int(cr["shape"].notna().sum()),
      "confidence:", int(cr["shape_confidence"].notna().sum()), "windows:", sorted(set(cr["shape_window"])))
root = Path("out/bids"); v = BIDSValidator()
files = [p for p in root.rglob("*") if p.is_file()]
print("BIDS (bids-validator is_bids):", sum(v.is_bids("/" + p.relative_to(root).as_posix()) for p in files),
      "of", len(files), "files valid;", "participants.tsv:",
      list(pd.read_csv(root / "participants.tsv", sep="\t")["participant_id"]))
side = json.loads(next(root.rglob("*_events.json")).read_text())["YoloSetup"]
print("  sidecar YoloSetup keys:", sorted(side))
for e in sorted(glob.glob("out/elan/*.eaf"))[:6]:
    eaf = Eaf(e); r = ET.parse(e).getroot()
    vals = [int(t.get("TIME_VALUE")) for t in r.iter("TIME_SLOT")]
    print("ELAN (pympi):", Path(e).name, "tiers", len(eaf.get_tier_names()), "slots in order", vals == sorted(vals),
          "lastUsedAnnotation", dict(eaf.properties)["lastUsedAnnotation"], "check_eaf", check_eaf(Path(e)),
          "answered shapes", len(eaf.get_ref_annotation_data_for_tier("robot answered shape")))
for b in sorted(glob.glob("out/boris/*.boris")):
    doc = json.loads(Path(b).read_text()); (obs,) = doc["observations"].values()
    print("BORIS:", Path(b).name, len(obs["events"]), "events, BORIS's checks:", boris_open_checks(doc),
          "vars:", {k: obs["independent_variables"][k] for k in ("condition", "experimenter", "seed")})
fig = json.loads(Path("out/report/figures.json").read_text())
for c, d in fig["condition_summaries"].items():
    print("report", c, {m: d[m] for m in ("touches", "responses_total", "latency_mean")})
PY
