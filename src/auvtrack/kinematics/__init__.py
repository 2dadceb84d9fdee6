"""The lecture's kinematics and its law (eq. 5-38).

J1, J2 and their products, masks, thrusters, the kinematic law and the kinematic plant.
"""
