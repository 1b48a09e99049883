# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0
