timeScheme: midpoint
