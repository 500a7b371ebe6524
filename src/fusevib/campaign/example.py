"""The built-in example campaign (``fusevib campaign --example``), as CAMPAIGN.toml text.

The thesis's UAV (default aircraft, 20 modes) flies 30 s records through moderate Dryden
turbulence at three airspeeds and three payload masses, four replicates each, with 4, 8 or 30
patches per wing; one predictor per layout (order 10) is fitted on the 25 m/s, no-payload
flight of replicate 1 and scores the 105 other cases: how the fit depends on the patch count,
and how it holds when the payload mass or the airspeed differs from training. It is written
as TOML (``fusevib campaign --write-example FILE``) so that a user can start from it.
"""

from __future__ import annotations

from fusevib.campaign.spec import CampaignSpec
from fusevib.campaign.spec_file import parse_campaign

EXAMPLE_TOML = """\
# fusevib campaign: the built-in example (fusevib campaign --example --out DIR).
# SI units throughout. Every case's seeds derive from the campaign seed and its coordinates.

[campaign]
seed = 2026                    # campaign seed
task = "fit-and-score"         # "fly", "fit-and-score" or "score"

[aircraft]
# file = "aircraft.toml"       # an aircraft TOML (fusevib init aircraft); default the thesis's UAV
n_modes = 20                   # modes of the FE model kept

[flight]
duration_s = 30.0              # s, each record
dt_s = 0.01                    # s, sample time
turbulence = "dryden"          # "dryden" or "vonkarman"

[chain]                        # the measurement chain after each patch
time_constant_s = 10.0         # s, the charge amplifier's high-pass
snr_db = 40.0                  # dB, white noise below the voltages

[payload]
position = [0.0, 0.0, 0.0]     # m, the payload point mass, from the fuselage centre

[sweep]                        # the cases are the product of these lists
seed = [1, 2, 3, 4]            # replicates
severity = ["moderate"]        # "light", "moderate", "severe"
airspeed_m_s = [20.0, 25.0, 30.0]
altitude_m = [100.0]
payload_kg = [0.0, 1.0, 2.0]   # kg, 0: no payload
patches = [4, 8, 30]           # k equal patches per wing, or a layout TOML file name
order = [10]                   # predictor order, or "auto"
lead_samples = [0]             # predict this many samples ahead

[train]                        # one predictor per layout, fitted on these cases; the rest scored
seed = [1]
airspeed_m_s = [25.0]
payload_kg = [0.0]

[predictor]
outputs = ["z", "rx", "ry"]    # heave, roll, pitch: what vertical gusts move
horizon = 15                   # block rows of the subspace fit
stable = false                 # keep the pole at z = 1 the high-pass puts in the dynamics
"""


def example_campaign() -> CampaignSpec:
    """Return the example campaign (:data:`EXAMPLE_TOML` parsed).

    Returns
    -------
    CampaignSpec
    """
    return parse_campaign(EXAMPLE_TOML, source="example campaign")
