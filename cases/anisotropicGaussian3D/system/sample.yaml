analytic:
  - name: phi_error
    field: phi
    expression: sqrt(0.000008/(((0.02+1.2*t)^2-0.64*t^2)*(0.02+t)))*exp(-0.5*(((0.02+1.2*t)*(x^2+y^2)+1.6*t*x*y)/((0.02+1.2*t)^2-0.64*t^2)+z^2/(0.02+t)))
