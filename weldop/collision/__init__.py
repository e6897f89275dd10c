"""All distance code: the whole arm against the part and fixtures (``arm``, coal through
Pinocchio), motions checked at a fine step (``motion``), robot against robot (``pair``)
and points against fixtures (``points``, analytic)."""
