"""What `trackride psd` does to an ingested channel, in scipy: read the channel CSV and
estimate the one-sided Welch density with a periodic Hann window, linear detrend per segment,
and the sample interval, segment and step that trackride used (read from its PSD JSON).
Usage: psd_reference.py CHANNEL_CSV PSD_JSON OUT_CSV"""
import json
import sys

import pandas as pd
from scipy import signal

src, psd_json, dst = sys.argv[1], sys.argv[2], sys.argv[3]
est = json.load(open(psd_json))["estimation"]
nperseg, step = est["segment_samples"], est["step_samples"]
df = pd.read_csv(src, usecols=["distance_m", "accel_mps2"], dtype="float64", engine="c")
f, p = signal.welch(df["accel_mps2"].to_numpy(), fs=1.0 / est["sample_interval"], window="hann",
                    nperseg=nperseg, noverlap=nperseg - step, detrend="linear", scaling="density")
pd.DataFrame({"frequency": f, "psd": p}).to_csv(dst, index=False)
