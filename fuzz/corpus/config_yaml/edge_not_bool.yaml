matching:
  mutual_check: maybe
