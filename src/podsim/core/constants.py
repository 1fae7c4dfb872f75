"""Physical constants and fixed reference values in SI units.

Written out rather than read from :mod:`scipy.constants` at import (which costs a noticeable
part of the command line's start-up); a test checks them against scipy's CODATA values. Air
properties are the standard-atmosphere values used throughout MODEL.md. The Hyperloop Alpha
values are the published figures a design is compared with (sizing and equilibrium reports),
not inputs.
"""

#: Standard gravity [m/s^2] (CGPM 1901, exact).
G0: float = 9.80665
#: Vacuum permeability [H/m] (CODATA 2022, as scipy.constants.mu_0).
MU0: float = 1.25663706127e-06
#: Specific gas constant of dry air [J/(kg K)] (MODEL.md §3a).
R_AIR: float = 287.05
#: Ratio of specific heats of air [-].
GAMMA_AIR: float = 1.4
#: Sutherland's law for air: reference viscosity [Pa s] at T_REF, T_REF [K], constant S [K]
#: (White, *Viscous Fluid Flow*, 3rd ed., Table 1-2).
SUTHERLAND_MU_REF: float = 1.716e-5
SUTHERLAND_T_REF: float = 273.15
SUTHERLAND_S: float = 110.4
#: Hyperloop Alpha's air budget for the cushions [kg/s] and its bearings' supply pressure [Pa]
#: (Musk 2013, passenger-plus-vehicle capsule): the yardsticks the sizing report and the
#: equilibrium compare the air flow and the supply pressure with.
ALPHA_AIR_BUDGET: float = 0.2
ALPHA_SUPPLY_PRESSURE: float = 11.2e3
