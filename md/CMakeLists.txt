# md/: the event-driven molecular-dynamics engine and its strip measurements (paper Section 2).
# Not yet built: see issue 4.
