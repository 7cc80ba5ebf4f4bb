"""Array layouts of the vehicle–track kernels (docs/model.md §1, §2): state slots and bodies, the
parameter vector ``par`` (``P_*``, SI units beside each), the index vector ``ix`` (``I_*``), the columns of
the element, lumped-bearing, motor and wheel tables and the per-step channel vector (``C_*``), as module
constants (numba compiles them in). The state layout is described in :mod:`simulator.core.vehicle`.
"""
from __future__ import annotations

# ---------------------------------------------------------------------------------------------
# layout constants (module globals are compile-time constants for numba)
NSLOT = 6
SX, SY, SZ, SRX, SRY, SRZ = 0, 1, 2, 3, 4, 5
B_CAR = 0
B_BOGIE = 1  # 1, 2
B_WHEEL = 3  # 3..6
B_HOUSING = 7  # 7..10
B_ROTOR = 11  # 11..14
B_SEAT = 15  # DE bearing seat (end-shield hub) of motor 1: x, z only, active when par[P_SEAT_ON] = 1
N_BODY = 16
N_VEH = N_BODY * NSLOT

# scalar parameter vector ``par`` indices
P_SPEED = 0  # V [m/s]
P_DT = 1  # macro step [s]
P_GRAV = 2  # g [m/s^2]
P_TORQUE = 3  # motor torque per motor [N m]
P_RAMP = 4  # torque ramp time [s] (0: constant)
P_RW = 5  # wheel rolling radius [m]
P_GHERTZ = 6  # Hertz constant G [m/N^(2/3)]
P_F11 = 7  # Kalker f11 at the reference wheel load [N]
P_PREF = 8  # reference wheel load for f11 [N]
P_MU = 9  # adhesion coefficient [-]
P_NWHEEL = 10  # wheels per equivalent axle [-] (2)
P_EU = 11  # rotor unbalance eccentricity [m]
P_IP = 12  # rotor polar inertia [kg m^2]
P_ID = 13  # rotor diametral inertia [kg m^2]
P_MROT = 14  # rotor mass [kg]
P_OMR = 15  # nominal rotor rate [rad/s]
P_OMW = 16  # nominal wheelset rate [rad/s]
P_RBP = 17  # pinion base radius [m]
P_RBG = 18  # gear base radius [m]
P_ZP = 19  # pinion teeth [-]
P_KBAR = 20  # mean mesh stiffness [N/m]
P_CM = 21  # mesh damping [N s/m]
P_U0 = 22  # mesh phase at t = 0 [-]
P_EPS = 23  # contact ratio [-]
P_EI = 24  # rail bending stiffness (equivalent beam) [N m^2]
P_MRAIL = 25  # rail mass per length (equivalent beam) [kg/m]
P_H = 26  # rail element length [m]
P_KP = 27  # pad stiffness per sleeper [N/m]
P_CP = 28  # pad damping [N s/m]
P_MS = 29  # sleeper mass [kg]
P_MB = 30  # ballast block mass [kg]
P_KB = 31  # ballast stiffness [N/m]
P_CB = 32  # ballast damping [N s/m]
P_KF = 33  # subgrade stiffness [N/m]
P_CF = 34  # subgrade damping [N s/m]
P_KW = 35  # ballast shear stiffness [N/m]
P_CW = 36  # ballast shear damping [N s/m]
P_WINDOW = 37  # track window beyond the outer wheels [m]
P_ETA_X0 = 38  # first abscissa of the irregularity table [m]
P_ETA_DX = 39  # spacing of the irregularity table [m]
P_T0 = 40  # start time of the torque ramp [s]
P_TORQUE0 = 41  # torque at t <= P_T0 [N m]
P_STE = 42  # static transmission error e [m]
P_MESH_ON = 43  # 1: TVMS, 0: constant mean stiffness
P_YDE = 44  # DE bearing station on the rotor axis [m]
P_CDE = 45  # viscous damper in parallel with the detailed DE bearing [N s/m]
P_RHO = 46  # target h·λ of the bearing sub-step count
P_SEAT_ON = 47  # 1: the DE bearing's outer ring sits in the seat body B_SEAT on the end-shield spring; 0: rigid
P_KSEAT = 48  # end-shield (seat) static stiffness, x and z [N/m]
P_SEAT_NL = 49  # number of Maxwell elements of the seat's loss-factor ladder (0: none, e.g. in statics)
P_LAD = 50  # 50 + 3i: element i's stiffness Δk_i [N/m], e^{-ω_i Δt} [-], 1 - (1 - e^{-ω_i Δt})/(ω_i Δt) [-]
MAX_LADDER = 20
N_PAR = P_LAD + 3 * MAX_LADDER

# integer index vector ``ix``
I_NNODE = 0  # rail nodes
I_NSLP = 1  # sleepers
I_OFF_RAIL = 2
I_OFF_SLP = 3
I_OFF_BAL = 4
I_NE = 5  # rail elements per sleeper bay
I_NLB = 6  # lumped bearings
I_NEL = 7  # bushing elements
I_NDOF = 8
I_DE_LUMPED = 9  # 1: DE bearing of motor 1 is in the lumped table; 0: detailed kernel
I_NHARM = 10
I_BSCHEME = 11  # DE bearing integrator: bearing.SCHEME_RK4 (0) or bearing.SCHEME_SEMI (1)
I_OFF_LAD = 12  # first state slot of the seat ladder's internal displacements q_i (x: i, z: NL + i); not Zhai-integrated
N_IX = 13

# bushing element table ``el`` columns
E_B1, E_B2 = 0, 1  # body indices (-1: reference moving at V)
E_L1 = 2  # 2,3,4: offset on body 1 (x, y, z) [m]
E_L2 = 5  # 5,6,7: offset on body 2
E_K = 8  # 8,9,10: kx, ky, kz [N/m]
E_C = 11  # 11,12,13: cx, cy, cz [N s/m]
N_ECOL = 14

# lumped bearing table ``lb`` columns (docs/model.md §2.9)
L_ROT, L_HOU, L_Y, L_KE, L_HALFCLR, L_CB, L_Z, L_RIN, L_ROU, L_EXP, L_CD, L_SD = range(12)
N_LCOL = 12  # L_CD, L_SD: cos and sin of the roller pitch 2π/Z

# motor table ``mot`` columns
M_WHEEL, M_HOUSING, M_ROTOR, M_NX, M_NZ, M_YP, M_S = range(7)
N_MCOL = 8

# wheel table ``whl`` columns
W_BODY, W_X0 = 0, 1

# per-step channel vector ``ch`` (before anti-aliasing); names/units in models.locomotive.CHANNELS
C_HOUS_AX, C_HOUS_AZ = 0, 1  # housing acceleration at DE station, motor 1
C_REL_X, C_REL_Z = 2, 3  # rotor minus housing displacement at DE station, motor 1
C_MESH = 4  # 4..7 mesh force, motors 1..4
C_WR = 8  # 8..11 wheel-rail normal force per axle
C_CREEP = 12  # 12..15 creep force per axle
C_WS_AX, C_WS_AZ = 16, 17  # wheelset 1 acceleration
C_BG_AX, C_BG_AZ = 18, 19  # bogie 1 acceleration (centre)
C_CB_AX = 20  # car body longitudinal acceleration
C_CB_AZF, C_CB_AZR = 21, 22  # car body vertical acceleration above bogie 1 / 2
C_DE_FX, C_DE_FZ = 23, 24  # force of DE bearing on the housing, motor 1
C_NIN1, C_NOU1 = 25, 26  # roller 1 inner/outer normal contact force
C_CAGE = 27  # cage speed [rad/s]
C_ROT_SPD = 28  # rotor speed [rad/s]
C_ETA1 = 29  # irregularity under wheel 1
C_RAIL1 = 30  # rail deflection under wheel 1
C_HOUS_AX2, C_HOUS_AZ2 = 31, 32  # housing acceleration at DE station, motor 2 (healthy reference)
C_SEAT_AX, C_SEAT_AZ = 33, 34  # acceleration of the DE bearing seat of motor 1 (where an accelerometer sits)
N_CH = 35
