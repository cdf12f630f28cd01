"""What the robot can tell from its own sensors.

Contact detection (Table I and the normal force), the contact-force estimate of eqs. (5)-(9), the
head's velocity.
"""
