# A co-design candidate whose MC rings about v = 0 after a dump (codesign c002432 of
# dehb optimise --objective closed-loop --designs 2750 --seed 1, main 7935a96): MC bore 27.0 mm,
# lead 1.23 mm, rotor 26.3 x 29.0 mm. On low_mu_80 its position loop swings the motor force
# +-2.8 kN at ~50 Hz while the MC stays within the still band; the stall test counted the
# push and the pull cycles together and named both front corners stuck at 6.2 s.
d_mc_mm: 27.026261612772938
l_s_mm: 1.229314386844635
tau_g: 0.39940803349018095
D_rot_mm: 26.31958402693272
L_rot_mm: 28.96277498453856
n_coils: 58
