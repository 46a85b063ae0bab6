/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::couplingFields

Description
    The fluid state the force models read, with derived fields (gradients,
    vorticity) built on first request in a coupling step and dropped at the
    next: a scene whose models never ask for a field never builds it.

\*---------------------------------------------------------------------------*/

#ifndef couplingFields_H
#define couplingFields_H

#include "volFields.H"
#include "uniformDimensionedFields.H"
#include "fvcGrad.H"
#include "fvcReconstruct.H"
#include "surfaceFields.H"

namespace Foam
{

class couplingFields
{
    const fvMesh& mesh_;
    const volVectorField& U_;
    const surfaceScalarField& phi_;
    const volScalarField& p_;
    const volScalarField& voidfraction_;
    const vector g_;
    const scalar rhoF_;
    const scalar muF_;

    mutable autoPtr<volVectorField> gradP_;
    mutable autoPtr<volVectorField> Uflux_;

public:

    couplingFields
    (
        const volVectorField& U,
        const surfaceScalarField& phi,
        const volScalarField& p,
        const volScalarField& voidfraction,
        const vector& g,
        const scalar rhoF,
        const scalar muF
    )
    :
        mesh_(U.mesh()),
        U_(U),
        phi_(phi),
        p_(p),
        voidfraction_(voidfraction),
        g_(g),
        rhoF_(rhoF),
        muF_(muF)
    {}

    const fvMesh& mesh() const { return mesh_; }
    const volVectorField& U() const { return U_; }
    const volScalarField& p() const { return p_; }
    const volScalarField& voidfraction() const { return voidfraction_; }
    const vector& g() const { return g_; }
    scalar rhoF() const { return rhoF_; }
    scalar muF() const { return muF_; }

    //- Gradient of the kinematic dynamic pressure (p - g.x) [m/s2]
    const volVectorField& gradP() const
    {
        if (!gradP_.valid())
        {
            gradP_.reset(new volVectorField("gradPcoupling", fvc::grad(p_)));
        }
        return gradP_();
    }

    //- Interstitial velocity rebuilt from the superficial face fluxes
    const volVectorField& Uflux() const
    {
        if (!Uflux_.valid())
        {
            Uflux_.reset
            (
                new volVectorField("Uflux", fvc::reconstruct(phi_)/voidfraction_)
            );
        }
        return Uflux_();
    }

    //- Forget the derived fields: the fluid has moved on
    void clearCache() const
    {
        gradP_.clear();
        Uflux_.clear();
    }
};

} // namespace Foam

#endif
