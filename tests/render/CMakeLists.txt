# (tests of this kind are added with their features)
