/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Function
    Foam::voidfractionFrameRate

Description
    (Omega x r).grad(eps) in the MRF zones, zero elsewhere [1/s]: the
    difference between the void fraction's change seen in the rotating frame
    and the lab-frame change the DEM's beads give.

    Why: in an MRF zone the fluxes are relative, phi = eps_f (U - Omega x r).S,
    and continuity in that frame reads

        d(eps)/dt|lab + (Omega x r).grad(eps) + div(phi) = 0,

    so the pressure equation needs this rate beside d(eps)/dt, or it makes a
    spurious volume source wherever eps varies round the axis. The
    conservative momentum equation, d(eps U)/dt + div(phi U), then carries
    -U times it, which the solver takes back (UEqn.H).

    It is the divergence of the frame's flux of eps, eps_f (Omega x r).S on
    the zones' faces, built by the same MRF call and face interpolation that
    make the flux relative (pEqn.H): for liquid at rest in the lab beside
    beads at rest, the two cancel face by face and nothing moves
    (tests/test_frame_terms.py).

\*---------------------------------------------------------------------------*/

#ifndef voidfractionFrameRate_H
#define voidfractionFrameRate_H

#include "fvCFD.H"
#include "MRFZoneList.H"

namespace Foam
{

inline tmp<volScalarField> voidfractionFrameRate
(
    const MRFZoneList& MRF,
    const volScalarField& voidfraction
)
{
    const fvMesh& mesh = voidfraction.mesh();
    const surfaceScalarField voidfractionf(fvc::interpolate(voidfraction));
    surfaceScalarField framePhi
    (
        IOobject("voidfractionFramePhi", mesh.time().timeName(), mesh),
        mesh,
        dimensionedScalar(dimVolume/dimTime, Zero)
    );
    MRF.makeAbsolute(voidfractionf, framePhi);
    return tmp<volScalarField>
    (
        new volScalarField("voidfractionFrameRate", fvc::div(framePhi))
    );
}

} // namespace Foam

#endif
