# filter tests added below
